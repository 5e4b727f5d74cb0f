"""Contact laws (components), damping calibration and binary impact measurement."""
from granflow.contact.base import ContactLaw, hertz_contact_time
from granflow.contact.hertz import Hertz
from granflow.contact.kuwabara_kono import KuwabaraKono
from granflow.contact.linear import Linear

BUILTIN_CONTACT_LAWS = (Hertz, KuwabaraKono, Linear)

__all__ = ["ContactLaw", "Hertz", "KuwabaraKono", "Linear", "BUILTIN_CONTACT_LAWS",
           "hertz_contact_time"]

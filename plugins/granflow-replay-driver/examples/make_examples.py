"""Write the example records: the paper's 100 Hz base (RMS velocity 0.54 m/s, eq. 3) sampled at
20 kHz for 5 periods (0.05 s, periodic), with a little noise, as

* ``sine_100hz_displacement.csv``: z = −a sin ωt + noise (σ = 2 nm), a vibrometer-like record;
* ``sine_100hz_acceleration.csv``: a ω² sin ωt + 9.81 + noise (σ = 0.1 m/s²), an accelerometer
  record with gravity in it.

Replayed with ``periodic: true`` both give the sine driver's z_b = a(1 − sin ωt) (offset shifts
the minimum to 0). Run ``python make_examples.py [DIRECTORY]``; the output is the same every time.
"""
import math
import sys
from pathlib import Path

import numpy as np

FREQUENCY = 100.0      # Hz
RMS_VELOCITY = 0.54    # m/s
SAMPLE_RATE = 20000.0  # Hz
PERIODS = 5
DISPLACEMENT_NOISE = 2e-9    # m
ACCELERATION_NOISE = 0.1     # m/s^2
GRAVITY = 9.81               # m/s^2, seen by an accelerometer at rest
SEED = 2015


def records():
    """{file name: (header, rows)} of the example records."""
    omega = 2 * math.pi * FREQUENCY
    amplitude = math.sqrt(2) * RMS_VELOCITY / omega
    t = np.arange(round(PERIODS * SAMPLE_RATE / FREQUENCY)) / SAMPLE_RATE
    rng = np.random.default_rng(SEED)
    displacement = -amplitude * np.sin(omega * t) + rng.normal(0.0, DISPLACEMENT_NOISE, t.size)
    acceleration = amplitude * omega**2 * np.sin(omega * t) + GRAVITY + rng.normal(0.0, ACCELERATION_NOISE, t.size)
    about = f"{FREQUENCY:g} Hz sine, RMS velocity {RMS_VELOCITY} m/s, {SAMPLE_RATE:g} Hz, {PERIODS} periods"
    return {"sine_100hz_displacement.csv": (f"# {about}, noise {DISPLACEMENT_NOISE:g} m\ntime[s],displacement[m]",
                                            zip(t, displacement)),
            "sine_100hz_acceleration.csv": (f"# {about}, gravity and noise {ACCELERATION_NOISE:g} m/s^2\n"
                                            "time[s],acceleration[m/s^2]", zip(t, acceleration))}


def write(directory):
    for name, (header, rows) in records().items():
        lines = [header] + [f"{t:.5f},{value:.9e}" for t, value in rows]
        (Path(directory) / name).write_text("\n".join(lines) + "\n", encoding="utf-8")


if __name__ == "__main__":
    write(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).parent)

"""List every registered component by kind, with the package it came from."""


def add_arguments(parser):
    pass


def main(args):
    from granflow.registry import KINDS, get_registry

    registry = get_registry()
    for kind, (_, _, words) in KINDS.items():
        print(f"{words}s:")
        for component in registry.components(kind):
            print(f"  {component.name:<20} {component.source:<24} {component.cls.__module__}.{component.cls.__qualname__}")
    return 0

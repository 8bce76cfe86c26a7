"""``python -m sixton_mpc.codegen``'s command line: the step of one MPC configuration (the node's
parameters, YAML values) as a buildable C bundle (codegen.generate). A module apart from codegen
so that no import cycle runs through them: the law is built by parameters.build_controller, which
imports codegen itself (the node's law is the generated step)."""
from __future__ import annotations

import argparse
import sys

import yaml
from sixton_core.vehicle import VehicleConfigError, load_vehicle

from .codegen import CodegenError, generate
from .formulation import MpcConfigError
from .parameters import build_controller


def main(argv: list[str] | None = None) -> int:
    """``python -m sixton_mpc.codegen --out DIR [--set NAME=VALUE ...]``: the step of one MPC
    configuration (the node's parameters, YAML values) as a buildable C bundle."""
    parser = argparse.ArgumentParser(prog="python -m sixton_mpc.codegen", description=main.__doc__)
    parser.add_argument("--out", required=True, help="directory for the generated bundle")
    parser.add_argument("--vehicle", default="", help="vehicle YAML (default: the installed sixton_vehicle.yaml)")
    parser.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                        help="an MPC parameter, e.g. profile=paper, precision=float, constraint_horizon=20")
    args = parser.parse_args(argv)
    params = {}
    for item in args.set:
        name, sep, value = item.partition("=")
        if not sep or not name:
            print(f"codegen: --set needs NAME=VALUE, got {item!r}", file=sys.stderr)
            return 2
        try:
            params[name] = yaml.safe_load(value)
        except yaml.YAMLError as exc:
            print(f"codegen: --set {name}: not a YAML value ({value!r}): {exc}".splitlines()[0], file=sys.stderr)
            return 2
    try:
        law = build_controller(load_vehicle(args.vehicle), params)
        out = generate(law, args.out)
    except (MpcConfigError, VehicleConfigError, CodegenError, OSError) as exc:
        print(f"codegen: {exc}", file=sys.stderr)
        return 2
    print(f"codegen: wrote the {law.qp.n_var}-variable, {law.qp.n_con}-row MPC step to {out} "
          f"({law.solver_settings.precision}); build it with: make -C {out} [arm]")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

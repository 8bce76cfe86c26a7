"""python -m sixton_bench [NAME [options]]: the benchmarks listed, or NAME run with its options."""
import importlib
import sys

from .harness import BENCHMARKS


def main(argv: list[str]) -> int:
    if not argv or argv[0] in ("-h", "--help", "list"):
        print("usage: python -m sixton_bench NAME [options]   (NAME --help: its options)\n")
        for name, what in BENCHMARKS.items():
            print(f"  {name:14s} {what}")
        return 0
    name, *rest = argv
    if name not in BENCHMARKS:
        print(f"sixton_bench: unknown benchmark {name!r}; known: {', '.join(BENCHMARKS)}", file=sys.stderr)
        return 2
    module = importlib.import_module(f"sixton_bench.{name}")
    sys.argv = [f"sixton_bench {name}", *rest]
    return module.main()


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

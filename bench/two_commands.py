"""The command line of the benchmarks that run two commands alternately (A B A B):
`SCRIPT [OPTIONS] -- CMD_A... -- CMD_B...`."""
import argparse
import sys


def parse(argv, doc, add_options):
    """Splits argv at its two `--`; returns (options, command A, command B). `add_options`
    adds the script's options to an ArgumentParser; exits with `doc` on a malformed line."""
    if argv.count("--") != 2:
        sys.exit(doc)
    first = argv.index("--")
    second = argv.index("--", first + 1)
    parser = argparse.ArgumentParser()
    add_options(parser)
    args = parser.parse_args(argv[:first])
    a, b = argv[first + 1:second], argv[second + 1:]
    if not a or not b:
        sys.exit(doc)
    return args, a, b

#!/usr/bin/env python3
"""Runs the pytest suite of the bindings for ctest: exit 77 (skip) when pytest is missing."""
import sys

try:
    import pytest
except ImportError:
    print("skipped: python3-pytest is not installed")
    sys.exit(77)
sys.exit(pytest.main(["-q", "-p", "no:cacheprovider", *sys.argv[1:]]))

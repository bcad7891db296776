"""Builds the optional C extension protocol._framing (the codec's fast path); the rest of the
packaging is in pyproject.toml. Without a C compiler or the Python headers the build of the
extension is skipped and protocol/framing.py's pure-Python splitter is used instead."""
from setuptools import Extension, setup

setup(ext_modules=[
    Extension("protocol._framing", ["protocol/_framing.c"], optional=True,
              extra_compile_args=["-O2", "-std=c11", "-Wall", "-Wextra"]),
])

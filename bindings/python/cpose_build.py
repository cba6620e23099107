"""cffi API-mode build of the cpose extension (cpose._cpose).

The cdef is the umbrella header run through the C preprocessor with CPOSE_CDEF defined (system
headers skipped, macros expanded), so every public declaration is visible from Python without a
hand-kept copy. The C sources are compiled into the extension, so `pip install ./bindings/python`
needs only a C compiler. Run directly with --inplace to build next to the package for development.
"""
import glob
import os
import re
import subprocess
import sys

from cffi import FFI

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.environ.get("CPOSE_SOURCE_DIR") or os.path.dirname(os.path.dirname(HERE))
INCLUDE = os.path.join(ROOT, "include")
SRC = os.path.join(ROOT, "src")


def _cdef_text():
    cc = os.environ.get("CC", "cc")
    header = os.path.join(INCLUDE, "cpose", "cpose.h")
    out = subprocess.run(
        [cc, "-E", "-P", "-DCPOSE_CDEF", "-I", INCLUDE, header],
        check=True, capture_output=True, text=True,
    ).stdout
    # size_t is known to cffi; drop blank lines and extern "C" guards (C++ only, absent in C).
    return re.sub(r"\n\s*\n", "\n", out)


def _sources():
    srcs = sorted(glob.glob(os.path.join(SRC, "*", "*.c")))
    # The LAPACKE backend is optional and never part of the core extension.
    return [s for s in srcs if os.sep + "lapacke" + os.sep not in s]


ffibuilder = FFI()
ffibuilder.cdef(_cdef_text())
ffibuilder.set_source(
    "cpose._cpose",
    "#include <cpose/cpose.h>\n",
    sources=[os.path.relpath(s, HERE) if os.path.commonpath([s, HERE]) == HERE else s for s in _sources()],
    include_dirs=[INCLUDE, SRC],
    extra_compile_args=["-std=c99", "-O3", "-fno-math-errno"],  # as the CMake build of the core
    libraries=["m"],
    # In-place development builds only: link even while some declared functions are not written
    # yet; they resolve lazily and fail only if called. pip install never does this, so there an
    # unimplemented declaration fails at import.
    extra_link_args=(["-Wl,--unresolved-symbols=ignore-all", "-Wl,-z,lazy"] if "--inplace" in sys.argv else []),
)

if __name__ == "__main__":
    if "--inplace" in sys.argv:
        import tempfile
        tmp = tempfile.mkdtemp(prefix="cpose-cffi-")  # per process: concurrent builds don't collide
        so = ffibuilder.compile(tmpdir=tmp, verbose=False)
        target = os.path.join(HERE, "cpose", os.path.basename(so))
        os.replace(so, target)
        with open(os.path.join(HERE, "cpose", "_dev_build"), "w") as f:
            f.write("in-place development build: lazy symbol binding\n")
        print(target)
    else:
        ffibuilder.compile(verbose=True)

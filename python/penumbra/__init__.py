"""penumbra: exact umbra, penumbra and full-light regions cast on a plane by convex polyhedra.

The C++ library's bindings live in penumbra._core (nanobind; src/python/module.cpp) and are
re-exported here: read_scene, parse_scene, generate, Scene (classify, irradiance,
irradiance_image, shadows, skeleton, ...). The tools are submodules, each with a console script
when installed with `pip install .`:
  penumbra.sweep          penumbra-sweep           sweeps of generated scenes on Dask
  penumbra.show_result    penumbra-show            draw a result.json with matplotlib
  penumbra.mitsuba_check  penumbra-mitsuba-check   the exact regions against Mitsuba 3
The `penumbra` command-line tool is installed beside them.
"""

try:
    from ._core import *  # noqa: F401,F403
except ImportError as e:  # the source tree's python/penumbra without a built module
    raise ImportError(
        "penumbra: the compiled module penumbra._core is missing (%s): build it (make build, then "
        "PYTHONPATH=build/python) or install the package (pip install .)" % e) from e

__version__ = "0.1.0"

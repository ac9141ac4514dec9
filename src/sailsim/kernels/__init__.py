"""Plain-array numba kernels (no config objects, no xarray, no import of the high-level
package). :mod:`.jit` decides how they are compiled; :mod:`.newmark` holds the integrators."""

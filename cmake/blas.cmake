# Eigen's dense products through OpenBLAS (EIGEN_USE_BLAS).
#
# The k x k products of a solve of Eq. 6 (the Hessian products and the preconditioner
# of the trust region, docs/solvers.md) and the n x k products of the basis and ZoomOut
# run 2-3x faster in OpenBLAS's kernels than in Eigen's own with x86-64's baseline
# SSE2: OpenBLAS picks AVX2/AVX-512 kernels at run time, so the binaries stay
# portable. (Compiling our code with -mavx2 instead is not an option: Debian's
# libceres is built for SSE2, and Eigen code compiled for AVX allocates with another
# alignment, so Eigen objects that cross into libceres crash when freed.)
#
# PCOFM_BLAS: AUTO (default) uses OpenBLAS when it is installed (Debian
# libopenblas-dev), ON requires it, OFF uses Eigen's kernels. Every target of this
# project is compiled the same way, so all of them take the same product path.
set(PCOFM_BLAS AUTO CACHE STRING "Eigen's products through OpenBLAS: AUTO (if installed), ON, OFF")
set_property(CACHE PCOFM_BLAS PROPERTY STRINGS AUTO ON OFF)
set(PCOFM_BLAS_LIBRARY "")
# The sanitized build (PCOFM_SANITIZE) keeps Eigen's own kernels: they are compiled
# with the instrumentation, OpenBLAS's are not.
if(PCOFM_SANITIZE AND PCOFM_BLAS STREQUAL "AUTO")
  message(STATUS "pcofm: BLAS off in the sanitized build (Eigen's kernels are instrumented)")
elseif(NOT PCOFM_BLAS STREQUAL "OFF")
  find_library(PCOFM_OPENBLAS_LIBRARY NAMES openblas)
  if(PCOFM_OPENBLAS_LIBRARY)
    set(PCOFM_BLAS_LIBRARY ${PCOFM_OPENBLAS_LIBRARY})
    add_compile_definitions(EIGEN_USE_BLAS PCOFM_HAVE_OPENBLAS)
  elseif(PCOFM_BLAS STREQUAL "ON")
    message(FATAL_ERROR "PCOFM_BLAS=ON, but libopenblas was not found (Debian: libopenblas-dev)")
  endif()
endif()
message(STATUS "pcofm: BLAS ${PCOFM_BLAS} -> ${PCOFM_BLAS_LIBRARY}")

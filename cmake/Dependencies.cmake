# Locate the Debian packages railmodal depends on. A missing one stops the
# configuration with the name of the Debian package to install
# (scripts/setup installs all of them).

macro(railmodal_require found what package)
  if(NOT ${found})
    message(FATAL_ERROR "railmodal: ${what} not found. Install the Debian package '${package}' "
                        "(or run scripts/setup as root).")
  endif()
endmacro()

# A library with one header and one shared object, as the imported target railmodal::<name>.
macro(railmodal_import_library name header library what package)
  find_path(${name}_INCLUDE_DIR ${header})
  find_library(${name}_LIBRARY ${library})
  railmodal_require(${name}_LIBRARY "${what}" ${package})
  add_library(railmodal::${name} INTERFACE IMPORTED)
  target_include_directories(railmodal::${name} INTERFACE ${${name}_INCLUDE_DIR})
  target_link_libraries(railmodal::${name} INTERFACE ${${name}_LIBRARY})
endmacro()

find_package(Eigen3 3.4 QUIET NO_MODULE)
railmodal_require(Eigen3_FOUND "Eigen 3.4" libeigen3-dev)

find_package(HDF5 QUIET COMPONENTS C)
railmodal_require(HDF5_FOUND "HDF5 (C library)" libhdf5-dev)

find_package(OpenMP QUIET COMPONENTS CXX)
railmodal_require(OpenMP_CXX_FOUND "OpenMP" "g++ (libgomp)")

find_package(nlohmann_json 3 QUIET)
railmodal_require(nlohmann_json_FOUND "nlohmann JSON" nlohmann-json3-dev)

find_package(CLI11 QUIET)
railmodal_require(CLI11_FOUND "CLI11" libcli11-dev)

find_package(tomlplusplus QUIET)
railmodal_require(tomlplusplus_FOUND "toml++" libtomlplusplus-dev)

# zlib: write_compressed deflates the chunks of the mode shapes itself, on every core (HDF5's deflate filter).
find_package(ZLIB QUIET)
railmodal_require(ZLIB_FOUND "zlib" zlib1g-dev)

find_package(OpenSSL QUIET)
railmodal_require(OpenSSL_FOUND "OpenSSL (SHA-256 of artifact inputs)" libssl-dev)

set(BLA_VENDOR OpenBLAS)
find_package(BLAS QUIET)
railmodal_require(BLAS_FOUND "OpenBLAS" libopenblas-dev)
find_package(LAPACK QUIET)
railmodal_require(LAPACK_FOUND "LAPACK (OpenBLAS)" libopenblas-dev)
find_path(LAPACKE_INCLUDE_DIR lapacke.h)
find_library(LAPACKE_LIBRARY lapacke)
railmodal_require(LAPACKE_LIBRARY "LAPACKE (C interface to LAPACK)" liblapacke-dev)
add_library(railmodal::lapacke INTERFACE IMPORTED)
target_include_directories(railmodal::lapacke INTERFACE ${LAPACKE_INCLUDE_DIR})
target_link_libraries(railmodal::lapacke INTERFACE ${LAPACKE_LIBRARY} ${LAPACK_LIBRARIES} ${BLAS_LIBRARIES})

# SuiteSparse 5.x ships no CMake configuration: find the headers and libraries.
find_path(SUITESPARSE_INCLUDE_DIR umfpack.h PATH_SUFFIXES suitesparse)
foreach(lib umfpack cholmod amd colamd camd ccolamd suitesparseconfig)
  find_library(SUITESPARSE_${lib}_LIBRARY ${lib})
  railmodal_require(SUITESPARSE_${lib}_LIBRARY "SuiteSparse library ${lib}" libsuitesparse-dev)
  list(APPEND SUITESPARSE_LIBRARIES ${SUITESPARSE_${lib}_LIBRARY})
endforeach()
railmodal_require(SUITESPARSE_INCLUDE_DIR "SuiteSparse headers (umfpack.h)" libsuitesparse-dev)
add_library(railmodal::suitesparse INTERFACE IMPORTED)
target_include_directories(railmodal::suitesparse INTERFACE ${SUITESPARSE_INCLUDE_DIR})
target_link_libraries(railmodal::suitesparse INTERFACE ${SUITESPARSE_LIBRARIES} ${LAPACK_LIBRARIES} ${BLAS_LIBRARIES})

# MUMPS, sequential build: the symmetric-indefinite LDLᵀ (with inertia) of the shifted pencils.
find_path(MUMPS_INCLUDE_DIR dmumps_c.h)
find_path(MUMPS_SEQ_INCLUDE_DIR mpi.h PATHS /usr/include/mumps_seq NO_DEFAULT_PATH)
railmodal_require(MUMPS_SEQ_INCLUDE_DIR "MUMPS (sequential) headers" libmumps-seq-dev)
foreach(lib dmumps_seq mumps_common_seq mpiseq_seq)
  find_library(MUMPS_${lib}_LIBRARY ${lib})
  railmodal_require(MUMPS_${lib}_LIBRARY "MUMPS library ${lib}" libmumps-seq-dev)
  list(APPEND MUMPS_LIBRARIES ${MUMPS_${lib}_LIBRARY})
endforeach()
add_library(railmodal::mumps INTERFACE IMPORTED)
target_include_directories(railmodal::mumps INTERFACE ${MUMPS_INCLUDE_DIR} ${MUMPS_SEQ_INCLUDE_DIR})
target_link_libraries(railmodal::mumps INTERFACE ${MUMPS_LIBRARIES} ${LAPACK_LIBRARIES} ${BLAS_LIBRARIES})

# Optional: OpenMPI and the MPI build of MUMPS (libmumps-dev), for build/bin/mpi/railmodal-eigs (slices and
# symmetry classes over ranks, docs/usage.md). Both MUMPS builds export the same symbols: an executable links
# one of them (modal/CMakeLists.txt chooses by its RAILMODAL_MPI property).
find_package(MPI QUIET COMPONENTS CXX)
find_library(MUMPS_MPI_dmumps_LIBRARY dmumps)
find_library(MUMPS_MPI_mumps_common_LIBRARY mumps_common)
if(MPI_CXX_FOUND AND MUMPS_MPI_dmumps_LIBRARY AND MUMPS_MPI_mumps_common_LIBRARY)
  set(RAILMODAL_WITH_MPI ON)
  add_library(railmodal::mumps_mpi INTERFACE IMPORTED)
  target_include_directories(railmodal::mumps_mpi INTERFACE ${MUMPS_INCLUDE_DIR})
  target_link_libraries(railmodal::mumps_mpi INTERFACE ${MUMPS_MPI_dmumps_LIBRARY}
    ${MUMPS_MPI_mumps_common_LIBRARY} MPI::MPI_CXX ${LAPACK_LIBRARIES} ${BLAS_LIBRARIES})
  message(STATUS "railmodal: MPI and the MPI MUMPS found: building bin/mpi/railmodal-eigs")
else()
  set(RAILMODAL_WITH_MPI OFF)
  message(STATUS "railmodal: no MPI or no MPI MUMPS (Debian openmpi-bin, libopenmpi-dev, libmumps-dev): "
                 "bin/mpi/railmodal-eigs and its test are not built")
endif()

# FFTW (double precision): the backend of Eigen's FFT for roughness profiles of any length.
railmodal_import_library(fftw fftw3.h fftw3 "FFTW 3" libfftw3-dev)

find_library(ARPACK_LIBRARY arpack)
railmodal_require(ARPACK_LIBRARY "ARPACK-ng" libarpack2-dev)
add_library(railmodal::arpack INTERFACE IMPORTED)
target_link_libraries(railmodal::arpack INTERFACE ${ARPACK_LIBRARY} ${LAPACK_LIBRARIES} ${BLAS_LIBRARIES})

railmodal_import_library(gmsh gmsh.h gmsh "gmsh SDK" libgmsh-dev)

if(RAILMODAL_BUILD_TESTS)
  find_package(GTest QUIET)
  railmodal_require(GTest_FOUND "GoogleTest" libgtest-dev)
endif()

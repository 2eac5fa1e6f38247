# Independent-oracle tests: our HMMs against GHMM (libghmm-dev, C) and pomegranate (python3).
# Label `unit`: they need only installed packages; the pomegranate test skips itself when
# /usr/bin/python3 cannot import pomegranate.
add_library(mimetic_oracle_support STATIC ghmm_support.cpp)
target_link_libraries(mimetic_oracle_support PUBLIC mimetic::learning ${MIMETIC_GHMM_LIBRARY}
  ${MIMETIC_LAPACKE_LIBRARY} PRIVATE mimetic_warnings)
target_include_directories(mimetic_oracle_support PUBLIC ${MIMETIC_GHMM_INCLUDE_DIR})

# lapack_shim.cpp is an object of the executable itself: in a static library nothing before
# libghmm.so would reference it, and the linker would drop it.
mimetic_add_test(test_oracle_hmm unit
  lapack_shim.cpp
  test_ghmm_oracle.cpp
  test_pomegranate_oracle.cpp
)
target_link_libraries(test_oracle_hmm PRIVATE mimetic_oracle_support mimetic::learning)
target_compile_definitions(test_oracle_hmm PRIVATE
  MIMETIC_POMEGRANATE_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/pomegranate_oracle.py")

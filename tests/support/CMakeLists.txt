# Support shared by the tests and the benches (added by the top level when either is
# built).

# Replaces the global operator new/delete of each executable that links it with
# counting ones (counting_allocator.hpp). An OBJECT library, so the replacements are
# always linked in (a static archive member is pulled only by an undefined symbol),
# and only into the executables that count allocations.
add_library(gyrod_counting_allocator OBJECT counting_allocator.cpp)
gyrod_target_defaults(gyrod_counting_allocator)

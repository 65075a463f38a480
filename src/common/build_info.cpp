#include "common/build_info.hpp"

#include "common/commit.hpp" // generated at build time (cmake/commit.cmake)

namespace ms {

const char* millsense_commit() {
    return MILLSENSE_GIT_COMMIT;
}

const char* millsense_physics_digest() {
    return MILLSENSE_PHYSICS_DIGEST;
}

} // namespace ms

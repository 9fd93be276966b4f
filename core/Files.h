#pragma once
// Whole files written so that a reader never sees half of one.
#include <string>

namespace softpath::core {

// Writes `text` to a temporary name of this process's own (so that shards writing into one
// directory do not clash), then renames it over `path`. Throws std::runtime_error when the
// write fails.
void writeFileAtomically(const std::string& path, const std::string& text);

}  // namespace softpath::core

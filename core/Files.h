#pragma once
// Whole files written so that a reader never sees half of one.
#include <string>

namespace softpath::core {

// Writes `text` to a temporary name of this process's own (so that shards writing into one
// directory do not clash), then renames it over `path`. Throws core::IoError (Error.h) naming the
// path and the system's reason (a full disk: "No space left on device") when the write fails,
// with the temporary file removed.
void writeFileAtomically(const std::string& path, const std::string& text);

}  // namespace softpath::core

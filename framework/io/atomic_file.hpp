// Files appear complete or not at all: written under a temporary name, flushed, then renamed.
#pragma once

#include <functional>
#include <string>

namespace cf {

// Writes `content` to `path` atomically.
void write_file_atomic(const std::string& path, const std::string& content);
// Calls write(tmp_path) to produce the file under a temporary name, then renames it to `path`.
void produce_file_atomic(const std::string& path, const std::function<void(const std::string&)>& write);

}  // namespace cf

// Reading an input file whole, with the errors every loader gives: a missing or unreadable file and
// a directory given as a file are InputErrors naming the path.
#pragma once

#include <string>

namespace yawlab {

std::string ReadInputFile(const std::string& path);

}  // namespace yawlab

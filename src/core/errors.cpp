#include "reemvs/core/errors.hpp"

#include <sstream>

namespace reemvs {
namespace {
std::string formatInputError(const std::string& file, const std::string& key, int line,
                             const std::string& what) {
  // ostringstream rather than operator+ chains: GCC 12 warns falsely (-Wrestrict) on those.
  std::ostringstream s;
  s << file;
  if (line > 0) s << ':' << line;
  s << ": ";
  if (!key.empty()) s << "key '" << key << "': ";
  s << what;
  return s.str();
}
}  // namespace

InputError::InputError(std::string file, std::string key, int line, const std::string& what)
    : std::runtime_error(formatInputError(file, key, line, what)),
      file_(std::move(file)),
      key_(std::move(key)),
      line_(line),
      detail_(what) {}

}  // namespace reemvs

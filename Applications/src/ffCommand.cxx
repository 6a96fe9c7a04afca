#include "ffCommand.h"
#include "ffInputError.h"

#include <filesystem>

namespace foldfree
{

void
CheckOutputPath(const std::string & path, bool overwrite, const std::string & option)
{
  if (!overwrite && std::filesystem::exists(path))
  {
    throw InputError("output file '" + path + "' (" + option +
                     ") already exists; pass --force to overwrite it, or choose another path");
  }
  const std::filesystem::path parent = std::filesystem::absolute(path).parent_path();
  if (!std::filesystem::is_directory(parent))
  {
    throw InputError("output file '" + path + "' (" + option + "): folder '" + parent.string() + "' does not exist");
  }
}

} // namespace foldfree

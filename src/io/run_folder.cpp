#include "molsph/io/run_folder.hpp"

#include <string>
#include <system_error>

namespace molsph {

void remove_earlier_run(const std::filesystem::path& dir) {
  std::error_code ec;
  for (const char* name : {"checkpoint", "particles.pvd", "final.csv", "series.csv"})
    std::filesystem::remove(dir / name, ec);
  for (const auto& e : std::filesystem::directory_iterator(dir / "vtk", ec)) {
    const std::string name = e.path().filename().string();
    if (name.starts_with("particles_") && name.ends_with(".vtp")) std::filesystem::remove(e.path(), ec);
  }
}

}  // namespace molsph

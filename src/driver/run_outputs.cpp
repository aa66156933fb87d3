#include "molsph/driver/run_outputs.hpp"

#include <system_error>

#include <fmt/format.h>

namespace molsph {

std::string step_control_text(const StepControl& s) {
  switch (s.mode) {
    case StepControl::Mode::fixed: return fmt::format("fixed dt = {:.6g} s", s.dt);
    case StepControl::Mode::cfl: return fmt::format("CFL rule, cfl = {:.6g}", s.cfl);
    case StepControl::Mode::adaptive:
      return fmt::format("adaptive, rtol = {:.3g}, atol = (v {:.3g}, x {:.3g}, rho {:.3g})", s.rtol,
                         s.atol_velocity, s.atol_position, s.atol_density);
  }
  return "";
}

std::string final_csv(const ConstStateView<kSceneDim>& y, const SphModel<kSceneDim>& model,
                      const std::vector<long>& ids) {
  std::string out = "id,x,y,vx,vy,rho,p,m\n";
  out.reserve(static_cast<std::size_t>(y.particles()) * 150);
  std::vector<long> internal(ids.size());
  for (std::size_t k = 0; k < ids.size(); ++k) internal[static_cast<std::size_t>(ids[k])] = static_cast<long>(k);
  for (long id = 0; id < y.particles(); ++id) {
    const long i = internal[static_cast<std::size_t>(id)];
    out += fmt::format("{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", id, y.x(0, i), y.x(1, i),
                       y.v(0, i), y.v(1, i), y.rho[i], model.eos.pressure(y.rho[i]), model.mass[i]);
  }
  return out;
}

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

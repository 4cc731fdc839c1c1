#include "methods/sph/sph_section.hpp"

#include <fmt/format.h>

#include "solvers/linear_solver.hpp"

namespace cf {

void parse_sph_section(const YamlCursor& top, Scene& s) {
  YamlCursor sph = top.child("sph");
  sph.allow_keys({"spacing", "smoothing_ratio", "sound_speed", "artificial_viscosity", "density_diffusion", "cfl", "max_density_error",
                  "skin", "viscosity", "implicit", "pressure", "implicit_pressure"});
  s.sph.pressure = sph.word("pressure", {"weakly_compressible", "implicit"}, "weakly_compressible") == "implicit"
                       ? PressureSolver::implicit
                       : PressureSolver::weakly_compressible;
  // Under implicit pressure the density advances with the new velocities in the solve, which has no
  // diffusion term.
  if (s.sph.pressure == PressureSolver::implicit && sph.has("density_diffusion"))
    sph.child("density_diffusion").fail("'density_diffusion' is not available with 'pressure: implicit'");
  if (sph.has("implicit_pressure")) {
    YamlCursor ip = sph.child("implicit_pressure");
    if (s.sph.pressure != PressureSolver::implicit) ip.fail("the implicit pressure solver's settings need 'pressure: implicit'");
    ip.expect_map();
    ip.allow_keys({"tolerance", "max_iterations", "max_unconverged_steps"});
    ImplicitPressureSpec& ps = s.sph.implicit_pressure;
    ps.tolerance = ip.quantity("tolerance", "", {0, 1, false, false}, ps.tolerance);
    ps.max_iterations = static_cast<int>(ip.integer("max_iterations", Range::closed(1, 100000), ps.max_iterations));
    ps.max_unconverged_steps =
        static_cast<int>(ip.integer("max_unconverged_steps", Range::closed(1, 1000000), ps.max_unconverged_steps));
  }
  s.sph.spacing = sph.quantity("spacing", "m", Range::positive());
  s.sph.smoothing_ratio = sph.quantity("smoothing_ratio", "", Range::closed(0.5, 3), 1.3);
  s.sph.sound_speed = sph.quantity("sound_speed", "m/s", Range::positive());
  s.sph.artificial_viscosity = sph.quantity("artificial_viscosity", "", Range::closed(0, 1), 0.1);
  s.sph.density_diffusion = sph.quantity("density_diffusion", "", Range::closed(0, 1), 0.0);
  s.sph.cfl = sph.quantity("cfl", "", {0, 1, false, true}, 0.3);
  s.sph.max_density_error = sph.quantity("max_density_error", "", {0, 1, false, true}, 0.2);
  s.sph.skin = sph.quantity("skin", "", Range::closed(0, 1), 0.25);
  s.sph.implicit_viscosity = sph.word("viscosity", {"explicit", "implicit"}, "explicit") == "implicit";
  if (sph.has("implicit")) {
    YamlCursor im = sph.child("implicit");
    if (!s.sph.implicit_viscosity) im.fail("the implicit solver's settings need 'viscosity: implicit'");
    im.expect_map();
    im.allow_keys({"tolerance", "max_iterations", "picard_iterations", "picard_tolerance", "preconditioner",
                   "max_unconverged_steps"});
    ImplicitViscositySpec& iv = s.sph.implicit;
    iv.tolerance = im.quantity("tolerance", "", {0, 1, false, false}, iv.tolerance);
    iv.max_iterations = static_cast<int>(im.integer("max_iterations", Range::closed(1, 100000), iv.max_iterations));
    iv.picard_iterations = static_cast<int>(im.integer("picard_iterations", Range::closed(1, 100), iv.picard_iterations));
    iv.picard_tolerance = im.quantity("picard_tolerance", "", {0, 1, false, false}, iv.picard_tolerance);
    preconditioner_from_string(im.word("preconditioner", preconditioner_names(), to_string(iv.preconditioner)),
                               iv.preconditioner);
    iv.max_unconverged_steps =
        static_cast<int>(im.integer("max_unconverged_steps", Range::closed(1, 1000000), iv.max_unconverged_steps));
  }
}

}  // namespace cf

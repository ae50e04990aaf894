// cmd_params.cpp - `slosh params`: the equivalent-model parameter table.
#include <cstdio>
#include <iostream>

#include "cli_args.hpp"
#include "commands.hpp"
#include "json.hpp"

namespace slosh {

const char *const kParamsHelp =
    "usage: slosh params [--radius R] [--height H] [--modes N] [--json]\n"
    "                    [--density RHO] [--viscosity NU] [--gravity G]\n"
    "\n"
    "Prints the parameters of the PMSD/PMD/PEN equivalent models (paper eqs. 12-17, 29)\n"
    "for a cylindrical container of radius R [m] filled to height H [m]:\n"
    "natural frequency omega_n, length l_n, mass m_n, height h_n above the undisturbed\n"
    "centre of mass, and damping ratio zeta_n, for N = 1..5 modes (default 3).\n"
    "Defaults: R = 0.049, H = 0.078, water at 20 degC (rho = 998.2 kg/m^3,\n"
    "nu = 1e-6 m^2/s), g = 9.80665 m/s^2. h/R must lie in 0.3..3 (warning outside\n"
    "the validated 0.6..1.6).\n";

int cmd_params(const std::vector<std::string> &argv)
{
    std::set<std::string> valued = kContainerOptions;
    valued.insert("modes");
    const Args a(argv, valued, {"json"});
    const int n = a.integer("modes", 3, 1, SLOSH_MAX_MODES);
    const slosh_params p = params_from_args(a, n);
    const slosh_container &c = p.container;
    if (a.flag("json")) {
        // Built whole first: a non-finite value stops the command before any output.
        auto num = [](double v, const char *key, int digits) { return json_number(v, key, digits); };
        std::string js = "{\n  \"radius\": " + num(c.radius, "radius", 9) + ",\n  \"height\": " +
                         num(c.fill_height, "height", 9) + ",\n  \"density\": " + num(c.density, "density", 9) +
                         ",\n  \"kinematic_viscosity\": " + num(c.kinematic_viscosity, "kinematic_viscosity", 9) +
                         ",\n  \"gravity\": " + num(c.gravity, "gravity", 9) + ",\n  \"liquid_mass\": " +
                         num(p.liquid_mass, "liquid_mass", 9) + ",\n  \"modes\": [\n";
        for (int i = 0; i < n; ++i) {
            const slosh_mode_params &m = p.mode[i];
            js += "    {\"n\": " + std::to_string(i + 1) + ", \"xi\": " + num(m.xi, "xi", 10) +
                  ", \"omega\": " + num(m.omega, "omega", 10) + ", \"length\": " + num(m.length, "length", 10) +
                  ", \"mass\": " + num(m.mass, "mass", 10) + ", \"height\": " + num(m.height, "height", 10) +
                  ", \"zeta\": " + num(m.zeta, "zeta", 10) + "}" + (i + 1 < n ? "," : "") + "\n";
        }
        js += "  ]\n}\n";
        std::fputs(js.c_str(), stdout);
        return 0;
    }
    std::printf("container: R = %.1f mm, h = %.1f mm, h/R = %.3f, m_F = %.4f kg\n", c.radius * 1e3,
                c.fill_height * 1e3, c.fill_height / c.radius, p.liquid_mass);
    std::printf("%2s %10s %12s %10s %10s %10s %8s\n", "n", "xi_n", "omega_n", "l_n", "m_n", "h_n", "zeta_n");
    std::printf("%2s %10s %12s %10s %10s %10s %8s\n", "", "", "[rad/s]", "[mm]", "[kg]", "[mm]", "");
    for (int i = 0; i < n; ++i) {
        const slosh_mode_params &m = p.mode[i];
        std::printf("%2d %10.5f %12.4f %10.1f %10.4f %10.1f %8.4f\n", i + 1, m.xi, m.omega, m.length * 1e3, m.mass,
                    m.height * 1e3, m.zeta);
    }
    return 0;
}

}  // namespace slosh

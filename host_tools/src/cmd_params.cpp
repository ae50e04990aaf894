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
        std::printf("{\n  \"radius\": %.9g,\n  \"height\": %.9g,\n  \"density\": %.9g,\n"
                    "  \"kinematic_viscosity\": %.9g,\n  \"gravity\": %.9g,\n  \"liquid_mass\": %.9g,\n"
                    "  \"modes\": [\n",
                    c.radius, c.fill_height, c.density, c.kinematic_viscosity, c.gravity, p.liquid_mass);
        for (int i = 0; i < n; ++i) {
            const slosh_mode_params &m = p.mode[i];
            std::printf("    {\"n\": %d, \"xi\": %.10g, \"omega\": %.10g, \"length\": %.10g, \"mass\": %.10g, "
                        "\"height\": %.10g, \"zeta\": %.10g}%s\n",
                        i + 1, m.xi, m.omega, m.length, m.mass, m.height, m.zeta, i + 1 < n ? "," : "");
        }
        std::printf("  ]\n}\n");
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

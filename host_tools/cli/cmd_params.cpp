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
    "Defaults: the papers' container, water at 20 degC and standard gravity (listed below).\n"
    "h/R must lie in 0.3..3 (warning outside the validated 0.6..1.6); R, rho, nu and g in\n"
    "their physical ranges (slosh_params.h).\n";

int cmd_params(const std::vector<std::string> &argv)
{
    CommandLine cl(kParamsHelp);
    const ContainerOptions container(cl);
    int n = 3;
    bool json = false;
    cl.integer("modes", n, 1, SLOSH_MAX_MODES, "N");
    cl.flag("json", json);
    cl.parse(argv);
    const slosh_params p = container.params(n);
    const slosh_container &c = p.container;
    if (json) {
        // Built whole first: a non-finite value stops the command before any output.
        Json js;
        js["radius"] = json_number(c.radius, "radius", 9);
        js["height"] = json_number(c.fill_height, "height", 9);
        js["density"] = json_number(c.density, "density", 9);
        js["kinematic_viscosity"] = json_number(c.kinematic_viscosity, "kinematic_viscosity", 9);
        js["gravity"] = json_number(c.gravity, "gravity", 9);
        js["liquid_mass"] = json_number(p.liquid_mass, "liquid_mass", 9);
        js["modes"] = Json::array();
        for (int i = 0; i < n; ++i) {
            const slosh_mode_params &m = p.mode[i];
            js["modes"].push_back({{"n", i + 1},
                                   {"xi", json_number(m.xi, "xi")},
                                   {"omega", json_number(m.omega, "omega")},
                                   {"length", json_number(m.length, "length")},
                                   {"mass", json_number(m.mass, "mass")},
                                   {"height", json_number(m.height, "height")},
                                   {"zeta", json_number(m.zeta, "zeta")}});
        }
        std::fputs(json_text(js).c_str(), stdout);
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

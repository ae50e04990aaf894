// estimator_trace - writes the double-precision estimator's height trace on
// one measured motion (a validation run folder: motion.csv, meta.json) for
// the golden-trace test, one row every 10th sample (10 ms at 1 kHz).
// usage: golden_estimator pmd|pmsd|lmsd|pen RUN_DIR OUT
//   pmd  PMD N = 3, PMSD map        pmsd PMSD N = 3 (alpha 0.58, w 2), PMSD map
//   lmsd LMSD N = 3, PMSD map       pen  PEN N = 1, PEN-tan map
#include <cstdio>
#include <cstring>
#include <exception>

#include "validation.hpp"

int main(int argc, char **argv)
{
    if (argc != 4) {
        std::fprintf(stderr, "usage: %s pmd|pmsd|lmsd|pen RUN_DIR OUT\n", argv[0]);
        return 2;
    }
    slosh::ValidationConfig cfg;
    cfg.n_modes = 3;
    const char *m = argv[1];
    if (std::strcmp(m, "pmd") == 0) {
        cfg.settings.config = {SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 0.0, 1};
    } else if (std::strcmp(m, "pmsd") == 0) {
        cfg.settings.config = {SLOSH_MODEL_PMSD, SLOSH_HEIGHT_PMSD, 0.58, 2};
    } else if (std::strcmp(m, "lmsd") == 0) {
        cfg.settings.config = {SLOSH_MODEL_LMSD, SLOSH_HEIGHT_PMSD, 0.0, 1};
    } else if (std::strcmp(m, "pen") == 0) {
        cfg.settings.config = {SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_TAN, 0.0, 1};
        cfg.n_modes = 1;
    } else {
        std::fprintf(stderr, "unknown model '%s'\n", m);
        return 2;
    }
    try {
        const slosh::ValidationRun run = slosh::validate_run(argv[2], cfg);
        std::FILE *f = std::fopen(argv[3], "w");
        if (f == nullptr) {
            std::perror(argv[3]);
            return 2;
        }
        const slosh::HeightTrace &tr = run.trace;
        std::fprintf(f, "t eta");
        for (size_t n = 0; n < tr.mode.size(); ++n) std::fprintf(f, " eta_%zu", n + 1);
        std::fprintf(f, "\n");
        for (size_t i = 0; i < tr.t.size(); i += 10) {
            std::fprintf(f, "%.17g %.17g", tr.t[i], tr.eta[i]);
            for (const auto &mode : tr.mode) std::fprintf(f, " %.17g", mode[i]);
            std::fprintf(f, "\n");
        }
        return std::fclose(f) == 0 ? 0 : 1;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 1;
    }
}

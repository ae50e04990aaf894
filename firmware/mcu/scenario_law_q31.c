/* scenario_law_q31.c - the fixed-point images' law: built in, or loaded over the link (see scenario_law.h). */
#include "scenario_law.h"

#include "slosh/slosh_builtin_law_q31.h"
#include "slosh/slosh_law_image_q31.h"

/* Half a segment is checked per tick while a loaded table is checked
 * (slosh_law_q31_checker_step): a segment's Bernstein bounds take 64-bit
 * divisions and 20 exact roots, and a whole one beside the tick could
 * overrun the period under QEMU at 62.5 M instructions/s. */

/* The built-in law's bounds, checked once at boot and kept: forgetting a
 * loaded law costs nothing. */
static slosh_law_q31_bounds builtin_bounds, loaded_bounds;
static int builtin_checked;
static const slosh_law_q31_bounds *bounds = &builtin_bounds;
static const slosh_law_q31 *law = &slosh_builtin_law_q31;
static const slosh_ctrl_q31_config *config = &slosh_builtin_law_q31_config;

static slosh_ctrl_q31_config loaded_config;
static slosh_law_q31 loaded_law;
/* The received image, its knots decoded in place. */
static union {
    uint8_t bytes[SCENARIO_LAW_IMAGE_BYTES];
    slosh_law_q31_knot knots[SCENARIO_LAW_IMAGE_BYTES / sizeof(slosh_law_q31_knot)];
} image;
static slosh_law_q31_checker checker;
static int loading;

slosh_status scenario_law_check(void)
{
    const slosh_status st = slosh_law_q31_check(&slosh_builtin_law_q31, slosh_builtin_law_q31_config.lin_fmt.level_shift,
                                                 slosh_builtin_law_q31_config.rot_fmt.level_shift, &builtin_bounds);
    builtin_checked = st == SLOSH_OK;
    return st;
}

slosh_status scenario_law_init(slosh_tick_ctrl *c) { return slosh_ctrl_q31_init(c, config); }

slosh_status scenario_law_play(slosh_tick_ctrl *c)
{
    if (bounds == &builtin_bounds && !builtin_checked) return SLOSH_E_STATE;
    return slosh_ctrl_q31_play_checked_law(c, law, bounds);
}

uint8_t *scenario_law_image(void) { return image.bytes; }

void scenario_law_forget(void)
{
    loading = 0;
    if (law != &loaded_law) return;
    law = &slosh_builtin_law_q31;
    config = &slosh_builtin_law_q31_config;
    bounds = &builtin_bounds;
}

slosh_status scenario_law_load(uint32_t len)
{
    scenario_law_forget();
    if (len > SCENARIO_LAW_IMAGE_BYTES) return SLOSH_E_RANGE;
    slosh_status st =
        slosh_law_q31_get_image(image.bytes, len, &loaded_config, &loaded_law, image.knots,
                                         (int32_t)(sizeof image.knots / sizeof image.knots[0]));
    if (st == SLOSH_OK)
        st = slosh_law_q31_checker_start(&checker, &loaded_law, loaded_config.lin_fmt.level_shift,
                                         loaded_config.rot_fmt.level_shift);
    loading = st == SLOSH_OK;
    return st;
}

int scenario_law_load_step(uint32_t *n_seg)
{
    if (!loading) return SLOSH_E_STATE;
    slosh_law_q31_bounds b;
    const int r = slosh_law_q31_checker_step(&checker, &b);
    if (r == 1) return 1;
    loading = 0;
    *n_seg = (uint32_t)loaded_law.n_seg;
    if (r != SLOSH_OK) return r;
    law = &loaded_law;
    config = &loaded_config;
    loaded_bounds = b;
    bounds = &loaded_bounds;
    return SLOSH_OK;
}

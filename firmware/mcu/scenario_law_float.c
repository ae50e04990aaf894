/* scenario_law_float.c - the float images' law: built in, or loaded over the link (see scenario_law.h). */
#include "scenario_law.h"

#include "slosh/slosh_builtin_law_f32.h"
#include "slosh/slosh_law_image.h"

/* Segments checked per tick while a loaded table is checked (the whole
 * 95-segment table of the built-in law took about two periods under QEMU). */
#define CHECK_SEGMENTS_PER_TICK 8

/* The built-in law's bounds, checked once at boot and kept: forgetting a
 * loaded law costs nothing. */
static slosh_law_bounds builtin_bounds, loaded_bounds;
static int builtin_checked;
static const slosh_law_bounds *bounds = &builtin_bounds;
static const slosh_law *law = &slosh_builtin_law_f32;
static const slosh_ctrl_config *config = &slosh_builtin_law_f32_config;

static slosh_ctrl_config loaded_config;
static slosh_law loaded_law;
/* The received image, its knots decoded in place (slosh_law_get_image: single-precision knots only). */
_Static_assert(sizeof(slosh_law_knot) == 4u * SLOSH_LAW_IMAGE_KNOT_WORDS, "in-place decoding needs 64-byte knots");
static union {
    uint8_t bytes[SCENARIO_LAW_IMAGE_BYTES];
    slosh_law_knot knots[SCENARIO_LAW_IMAGE_BYTES / sizeof(slosh_law_knot)];
} image;
static slosh_law_checker checker;
static int loading;

slosh_status scenario_law_check(void)
{
    const slosh_status st = slosh_law_check(&slosh_builtin_law_f32, &builtin_bounds);
    builtin_checked = st == SLOSH_OK;
    return st;
}

slosh_status scenario_law_init(slosh_tick_ctrl *c) { return slosh_ctrl_init(c, config); }

slosh_status scenario_law_play(slosh_tick_ctrl *c)
{
    if (bounds == &builtin_bounds && !builtin_checked) return SLOSH_E_STATE;
    return slosh_ctrl_play_checked_law(c, law, bounds);
}

uint8_t *scenario_law_image(void) { return image.bytes; }

void scenario_law_forget(void)
{
    loading = 0;
    if (law != &loaded_law) return;
    law = &slosh_builtin_law_f32;
    config = &slosh_builtin_law_f32_config;
    bounds = &builtin_bounds;
}

slosh_status scenario_law_load(uint32_t len)
{
    scenario_law_forget();
    if (len > SCENARIO_LAW_IMAGE_BYTES) return SLOSH_E_RANGE;
    slosh_status st = slosh_law_get_image(image.bytes, len, &loaded_config, &loaded_law, image.knots,
                                         (int32_t)(sizeof image.knots / sizeof image.knots[0]));
    if (st == SLOSH_OK) st = slosh_law_checker_start(&checker, &loaded_law);
    loading = st == SLOSH_OK;
    return st;
}

int scenario_law_load_step(uint32_t *n_seg)
{
    if (!loading) return SLOSH_E_STATE;
    slosh_law_bounds b;
    const int r = slosh_law_checker_run(&checker, CHECK_SEGMENTS_PER_TICK, &b);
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

/* slosh_status.c - text for status codes (see slosh_status.h). */
#include "slosh/slosh_status.h"

const char *slosh_status_str(slosh_status s)
{
    switch (s) {
    case SLOSH_OK: return "ok";
    case SLOSH_WARN_UNVALIDATED_RANGE: return "h/R outside the validated range 0.6..1.6";
    case SLOSH_E_NULL: return "null pointer";
    case SLOSH_E_NONFINITE: return "non-finite input";
    case SLOSH_E_RANGE: return "input out of range";
    case SLOSH_E_UNSUPPORTED: return "unsupported model/height-formula combination";
    case SLOSH_E_SINGULAR: return "state left the model's valid region";
    case SLOSH_E_STATE: return "not initialised";
    }
    return "unknown status";
}

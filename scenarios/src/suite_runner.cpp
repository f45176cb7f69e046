// (filled in by the integration step)
#include "thermo/scenarios/scenario.h"

// A low module reaching up: the layering check must name this line.
#include "rigcal/high/high.h"

// fixture: allowed include
#include "algo/base/pose.hpp"

#pragma once
// fixture: algo must not include a driver
#include "drivers/clamp_bank/clamp_bank.hpp"

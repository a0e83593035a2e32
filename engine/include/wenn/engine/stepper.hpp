#pragma once
// Kept so that existing includes keep working; the API is in run.hpp.
#include "wenn/engine/run.hpp"

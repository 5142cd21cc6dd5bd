#include "experiments/engine/seeds.hpp"

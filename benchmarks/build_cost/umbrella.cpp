// build_cost.sh: the umbrella header alone (parsing, no servo instantiated).
#include <parallax/parallax.hpp>

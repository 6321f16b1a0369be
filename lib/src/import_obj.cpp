// In progress.
#include "md2/md2.hpp"

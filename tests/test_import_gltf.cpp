// In progress.
#include <gtest/gtest.h>

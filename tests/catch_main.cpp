// Catch2's main, compiled from the header for cross builds (Debian ships the library for the host only).
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>

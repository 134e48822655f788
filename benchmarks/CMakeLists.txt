# Benchmark executables are added here.

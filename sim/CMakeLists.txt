# The MuJoCo 2.2 harness (target vamm::sim) is added here.

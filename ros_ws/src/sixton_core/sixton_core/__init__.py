"""What every Sixton package shares (no ROS in the algorithm modules)."""

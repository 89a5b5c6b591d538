"""Recording, reading and recovering runs as rosbag2 (MCAP) bags."""

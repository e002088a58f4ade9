"""pneuservo_ros: thin ROS 2 nodes around the pneuservo_sim plant and pneuservo_design law."""

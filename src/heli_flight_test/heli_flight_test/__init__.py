"""Flight-test tools: record, recover and read rosbag2 flights; scripted stick inputs."""

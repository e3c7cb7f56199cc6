"""rclpy helpers every node package of the suite shares (no model, no messages of its own)."""

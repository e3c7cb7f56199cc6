"""Example controller stack: LQR hover and speed hold from the linearizer service."""

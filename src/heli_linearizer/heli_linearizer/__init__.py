"""Trim and linearize services, modal report and the heli command-line tool."""

"""lgp: a Logic-Geometric Programming planner that plans with tools and makes tools."""

__version__ = "0.1.0"

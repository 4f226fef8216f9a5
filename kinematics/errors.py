"""Exceptions of the kinematics package."""


class KinematicsError(ValueError):
    """Base of the errors raised by `kinematics` for inputs it cannot handle."""


class UnreachableError(KinematicsError):
    """A pose that a leg cannot reach (its inverse-kinematics discriminant is negative)."""

    def __init__(self, message: str, leg: int, discriminant: float):
        super().__init__(message)
        self.leg = leg
        self.discriminant = discriminant


class NotOnManifoldError(KinematicsError):
    """A pose that is not on the transition manifold between two modes."""

"""colornav: a reference reproduction of a contact-driven, colour-discriminating navigation
network."""

__version__ = "0.1.0"

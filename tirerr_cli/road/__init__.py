"""road stage."""

"""Request/response models (pydantic v2), one module per area; units in every field name."""

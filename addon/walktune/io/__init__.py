"""File formats and file handling with no Blender in them: atomic writes, validated JSON."""

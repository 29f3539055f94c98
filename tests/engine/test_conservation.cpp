// placeholder: filled in by the verification work

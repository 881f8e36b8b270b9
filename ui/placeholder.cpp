namespace mar::ui { int uiPlaceholder() { return 0; } }

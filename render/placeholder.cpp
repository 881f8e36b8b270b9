namespace mar::render { int renderPlaceholder() { return 0; } }

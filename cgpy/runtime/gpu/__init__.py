"""The GPU runner: moderngl (EGL headless), uniform upload, draw, read-back."""

"""Generated code of the closed-form model in Python, C and Octave: :func:`generate`.

The public module ``spacedyn.codegen``: it re-exports what the layers below define (see ARCHITECTURE.md)."""


from spacedyn.backends.codegen import (
    LANGUAGES,
    CodegenError,
    Function,
    GeneratedCode,
    Program,
    build_program,
    generate,
    write_atomically,
)

__all__ = [
    "CodegenError", "GeneratedCode", "LANGUAGES", "Program", "Function", "build_program", "generate",
    "write_atomically"
]

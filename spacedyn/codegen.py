"""Generated code of the closed-form model in Python, C and Octave: :func:`generate`; the generated Python
imported (:meth:`GeneratedCode.load_python`) and the generated C compiled and called
(:meth:`GeneratedCode.compile_c`, a :class:`CompiledC`) from Python.

The public module ``spacedyn.codegen``: it re-exports what the layers below define (see ARCHITECTURE.md)."""


from spacedyn.backends.codegen import (
    C_FLAGS,
    LANGUAGES,
    CodegenError,
    CompiledC,
    CompilerError,
    Function,
    GeneratedCode,
    Program,
    build_program,
    generate,
    write_atomically,
)

__all__ = [
    "C_FLAGS", "CodegenError", "CompiledC", "CompilerError", "GeneratedCode", "LANGUAGES", "Program", "Function", "build_program", "generate",
    "write_atomically"
]

# halewing::modal: shift-invert eigen solve, mode labels, MAC tracking, uniform-beam theory,
# spanwise sampling and modal export. Depends on fem (data types), Spectra and CHOLMOD.
halewing_module(halewing_modal PUBLIC halewing_fem Spectra::Spectra PRIVATE ${CHOLMOD_LIB} ${SUITESPARSECONFIG_LIB} ${CMAKE_DL_LIBS} INCLUDES ${CHOLMOD_INC})

# Embeds gl/shaders/*.glsl into one generated C++ file at build time, so the
# binary needs no shader files at run time and edits to a .glsl rebuild it.
set(LUCENT_EMBED_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/embed_shaders_script.cmake)

function(lucent_embed_shaders output)
  add_custom_command(
    OUTPUT ${output}
    COMMAND ${CMAKE_COMMAND} -DOUTPUT=${output} "-DINPUTS=${ARGN}" -P ${LUCENT_EMBED_SCRIPT}
    DEPENDS ${ARGN} ${LUCENT_EMBED_SCRIPT}
    COMMENT "Embedding shaders"
    VERBATIM)
endfunction()

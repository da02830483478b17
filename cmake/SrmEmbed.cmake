# srm_embed_files(<output.cpp> <file>...): compile text files into the library, so that the embedded test maps
# work from any folder. Generates srm::evaluation::detail::embeddedFiles() returning {file name, content} pairs.
function(srm_embed_files output)
    set(files ${ARGN})
    add_custom_command(
        OUTPUT ${output}
        COMMAND ${CMAKE_COMMAND} -DOUTPUT=${output} "-DFILES=${files}" -P ${PROJECT_SOURCE_DIR}/cmake/SrmEmbedScript.cmake
        DEPENDS ${files} ${PROJECT_SOURCE_DIR}/cmake/SrmEmbedScript.cmake
        COMMENT "Embedding test maps"
        VERBATIM)
endfunction()

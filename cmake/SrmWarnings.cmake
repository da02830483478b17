# srm_set_warnings(<target>): the project's one warning set; -Werror when SRM_WARNINGS_AS_ERRORS is ON (CI).
function(srm_set_warnings target)
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Wnon-virtual-dtor)
    if(SRM_WARNINGS_AS_ERRORS)
        target_compile_options(${target} PRIVATE -Werror)
    endif()
endfunction()

# Warnings every project target gets: -Wall -Wextra and a few that catch numeric slips.
function(qc_set_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wshadow -Wdouble-promotion -Wnon-virtual-dtor -Wcast-align
    $<$<BOOL:${QC_WERROR}>:-Werror>)
endfunction()
option(QC_WERROR "Treat warnings as errors" ON)

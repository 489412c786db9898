# QC_SANITIZE=ON builds everything with AddressSanitizer + UndefinedBehaviorSanitizer (debug preset).
option(QC_SANITIZE "Build with ASan + UBSan" OFF)
if(QC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

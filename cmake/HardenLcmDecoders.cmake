# Run after lcm-gen (cmake -DDIR=<folder of generated .hpp> -P HardenLcmDecoders.cmake): makes
# lcm-gen's C++ decoders safe on untrusted bytes. As generated (lcm-gen 1.3.1), a string's length
# field is checked only against the bytes left: a length of 0 or below reaches
# std::string::assign(p, len - 1), which throws, or for INT32_MIN overflows to 2^31 - 1 and copies
# 2 GiB from a datagram of 63 bytes; a negative or huge array size reaches vector::resize. Every
# string length must be at least 1 (its terminator) and every array size at most the bytes left
# (each element takes one or more), else the decoder returns -1 like any other short message.
# The build fails if a header's decoders do not have the shape this expects.
cmake_minimum_required(VERSION 3.25)
# (No pattern below matches a ';': CMake lists are ';'-separated.)
file(GLOB headers "${DIR}/*.hpp")
foreach(h ${headers})
  file(READ "${h}" text)
  if(text MATCHES "pronk: hardened")
    continue()
  endif()
  string(REGEX MATCHALL "if\\(__[a-z_0-9]+_len__ > maxlen - pos\\) return -1" strings "${text}")
  string(REGEX MATCHALL "int32_t __[a-z_0-9]+_len__" length_vars "${text}")
  list(LENGTH strings n_strings)
  list(LENGTH length_vars n_vars)
  if(NOT n_strings EQUAL n_vars)
    message(FATAL_ERROR "${h}: ${n_vars} string lengths but ${n_strings} length checks of the known shape")
  endif()
  string(REGEX REPLACE "if\\(__([a-z_0-9]+)_len__ > maxlen - pos\\) return -1;"
                       "if(__\\1_len__ < 1 || __\\1_len__ > maxlen - pos) return -1;" text "${text}")
  string(REGEX REPLACE "\n( *)this->([a-z_0-9]+)\\.resize\\(this->([a-z_0-9]+)\\);"
                       "\n\\1if(this->\\3 < 0 || this->\\3 > maxlen - pos) return -1;\n\\1this->\\2.resize(this->\\3);"
                       text "${text}")
  string(REGEX MATCHALL "resize\\(this->" sized "${text}")
  string(REGEX MATCHALL "this->[a-z_0-9]+ > maxlen - pos" guarded "${text}")
  list(LENGTH sized n_sized)
  list(LENGTH guarded n_guarded)
  if(NOT n_sized EQUAL n_guarded)
    message(FATAL_ERROR "${h}: ${n_sized} variable-size arrays but ${n_guarded} size checks")
  endif()
  file(WRITE "${h}" "// pronk: hardened by cmake/HardenLcmDecoders.cmake\n${text}")
endforeach()

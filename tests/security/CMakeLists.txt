shipauto_test(security_test integration SOURCES security_test.cpp
              LIBS shipauto_dds shipauto_idl TIMEOUT 120)

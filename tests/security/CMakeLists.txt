shipauto_test(security_test integration SOURCES security_test.cpp ../integration/process.cpp
              LIBS shipauto_dds shipauto_idl TIMEOUT 120)

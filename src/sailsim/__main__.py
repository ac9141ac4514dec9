from sailsim.cli import main

main()

from glob import glob

from setuptools import find_packages, setup

package_name = "eaxle_can"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    package_data={package_name: ["dbc/*.dbc", "config/*.yaml", "py.typed"]},
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{package_name}"]),
        (f"share/{package_name}", ["package.xml"]),
        (f"lib/{package_name}", ["scripts/bridge", "scripts/ecu"]),
        (f"share/{package_name}/dbc", glob("eaxle_can/dbc/*.dbc")),
        (f"share/{package_name}/config", glob("eaxle_can/config/*.yaml")),
    ],
    python_requires=">=3.10",
    install_requires=[
        "eaxle_params",
        "eaxle_model",
        "eaxle_runtime",
        "eaxle_analysis",
        "cantools>=39.4",
        "crccheck>=1.0",
        "python-can>=4.3",
        "msgpack>=1.0",
        "numpy>=1.26",
    ],
    zip_safe=True,
    maintainer="eaxle maintainers",
    maintainer_email="maintainers@users.noreply.eaxle.example",
    description="CAN link of the eaxle graph",
    license="Apache-2.0",
    tests_require=["pytest"],
)
